# Joint parameters: armature, viscous and Coulomb friction (SI units)
joints:
  hook_bar_viscous_nms_rad:
    value: 0.09784001415669998
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.127, ZB_pd_1x 0.112, FB_pd_1x_
      0.237, BF_tvlqr_1x 0.206, ZF_pd_1x 0.584'
  elbow_viscous_nms_rad:
    value: 0.04464558521320186
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.127, ZB_pd_1x 0.112, FB_pd_1x_
      0.237, BF_tvlqr_1x 0.206, ZF_pd_1x 0.584'
  elbow_armature_kg_m2:
    value: 0.005211020889533338
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.127, ZB_pd_1x 0.112, FB_pd_1x_
      0.237, BF_tvlqr_1x 0.206, ZF_pd_1x 0.584'
  elbow_coulomb_nm:
    value: 0.0005456952694126438
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.127, ZB_pd_1x 0.112, FB_pd_1x_
      0.237, BF_tvlqr_1x 0.206, ZF_pd_1x 0.584'
  elbow_torque_scale:
    value: 0.8992212014943113
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.127, ZB_pd_1x 0.112, FB_pd_1x_
      0.237, BF_tvlqr_1x 0.206, ZF_pd_1x 0.584'
# Sensors: how the robot's logged state differs from the true one
sensors:
  elbow_encoder_offset_rad:
    value: 0.0248
    source: 'measured: the B resting poses of BF_pd_5x and BF_tvlqr_1x (first samples) against the
      scene''s B rest with the mesh hooks (-0.5094, -1.9952): logged q2 - scene q2 and scene q1 -
      logged q1, four estimates 0.020-0.029, mean 0.0248. FB_pd_1x_''s F pose would say 0.040 (q2)
      and 0.069 (q1): not one offset (another session''s IMU?), not used'
