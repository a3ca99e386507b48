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
inertial:
  arms:
    arm1_mass_kg:
      value: 1.0419
      source: 'the URDF''s total mass (weighed, the scale''s choice) less arm 2''s; the SEs are the fitted
        total mass''s, 0.11 / 0.17; fitted by acromonk sysid --base-parameters (weighted least squares
        on inverse dynamics, 8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4,
        BF_pd_5x#5, ZB_pd_1x#1, FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error
        N m: BF_pd_5x#1 0.115, BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144,
        ZB_pd_1x#1 0.070, FB_pd_1x_#1 0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079'
    arm1_moment_y_kg_m:
      value: 0.22563512297000474
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.03, leave-one-swing-out 0.047'
    arm1_moment_z_kg_m:
      value: -0.012616315189862675
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.0048, leave-one-swing-out 0.0055'
    arm1_inertia_kg_m2:
      value: 0.058631988624188586
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.0095, leave-one-swing-out 0.015'
    arm2_mass_kg:
      value: 0.631065
      source: 'URDF (a point mass on the elbow''s axis belongs to either arm: not identifiable); fitted
        by acromonk sysid --base-parameters (weighted least squares on inverse dynamics, 8 Hz zero-phase
        low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1, FB_pd_1x_#1;
        held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115, BF_pd_5x#2 0.137,
        BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1 0.109, BF_tvlqr_1x#1
        0.108, ZF_pd_1x#1 0.079'
    arm2_moment_y_kg_m:
      value: 0.08735938495331426
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.0053, leave-one-swing-out 0.0042'
    arm2_moment_z_kg_m:
      value: -0.0010089616306379414
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.0037, leave-one-swing-out 0.0031'
    arm2_inertia_kg_m2:
      value: 0.01685257508334725
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.0016, leave-one-swing-out 0.0015'
  joints:
    hook_bar_viscous_nms_rad:
      value: 0.026174820594578634
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.023, leave-one-swing-out 0.0059'
    elbow_viscous_nms_rad:
      value: 0.01769030456033169
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.015, leave-one-swing-out 0.0033'
    elbow_armature_kg_m2:
      value: 0.0049977840509844145
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.0015, leave-one-swing-out 0.00082'
    elbow_coulomb_nm:
      value: 0.11558549993216288
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.065, leave-one-swing-out 0.0059'
    elbow_torque_scale:
      value: 1.062454886917069
      source: 'fitted by acromonk sysid --base-parameters (weighted least squares on inverse dynamics,
        8 Hz zero-phase low-pass) on BF_pd_5x#1, BF_pd_5x#2, BF_pd_5x#3, BF_pd_5x#4, BF_pd_5x#5, ZB_pd_1x#1,
        FB_pd_1x_#1; held out BF_tvlqr_1x#1, ZF_pd_1x#1; RMS elbow torque error N m: BF_pd_5x#1 0.115,
        BF_pd_5x#2 0.137, BF_pd_5x#3 0.128, BF_pd_5x#4 0.144, BF_pd_5x#5 0.144, ZB_pd_1x#1 0.070, FB_pd_1x_#1
        0.109, BF_tvlqr_1x#1 0.108, ZF_pd_1x#1 0.079; SE formal 0.067, leave-one-swing-out 0.11; the URDF''s
        total mass (weighed) fixes the scale'
