# Joint parameters: armature, viscous and Coulomb friction (SI units); sensors
joints:
  hook_bar_viscous_nms_rad:
    value: 0.07073780972168099
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.089, ZB_pd_1x 0.131, FB_pd_1x_
      0.254, BF_tvlqr_1x 0.113, ZF_pd_1x 0.572'
  elbow_viscous_nms_rad:
    value: 0.038344923947804324
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.089, ZB_pd_1x 0.131, FB_pd_1x_
      0.254, BF_tvlqr_1x 0.113, ZF_pd_1x 0.572'
  elbow_armature_kg_m2:
    value: 0.005583088905086655
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.089, ZB_pd_1x 0.131, FB_pd_1x_
      0.254, BF_tvlqr_1x 0.113, ZF_pd_1x 0.572'
  elbow_coulomb_nm:
    value: 4.48334996244748e-06
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.089, ZB_pd_1x 0.131, FB_pd_1x_
      0.254, BF_tvlqr_1x 0.113, ZF_pd_1x 0.572'
  elbow_torque_scale:
    value: 0.8908047389663095
    source: 'fitted by acromonk sysid (differential evolution, first swings) on BF_pd_5x, ZB_pd_1x, FB_pd_1x_;
      held out BF_tvlqr_1x, ZF_pd_1x; RMS position error rad: BF_pd_5x 0.089, ZB_pd_1x 0.131, FB_pd_1x_
      0.254, BF_tvlqr_1x 0.113, ZF_pd_1x 0.572'
sensors:
  elbow_encoder_offset_rad:
    value: 0.0248
    source: 'measured: the B resting poses of BF_pd_5x and BF_tvlqr_1x (first samples) against the scene''s
      B rest with the mesh hooks (-0.5094, -1.9952): logged q2 - scene q2 and scene q1 - logged q1, four
      estimates 0.020-0.029, mean 0.0248. FB_pd_1x_''s F pose would say 0.040 (q2) and 0.069 (q1): not
      one offset (another session''s IMU?), not used'
