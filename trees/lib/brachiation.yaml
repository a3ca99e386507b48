# Building blocks of brachiation (paper Sec. III-A), included by the shipped missions.
# Fixed points: Z (hanging), B (swing hook on the bar behind), F (on the bar ahead).
# Recoveries fly their own controller, tvlqr unless a mission says otherwise: a ZF or ZB
# from rest pumps for ~4 s, and only full-state feedback corrects the unactuated shoulder's
# drift on the way (measured, recovery_demo: ZF with tvlqr lands 10/10 seeds, with pd the
# mission completes 7/10, its ZF 0.1 rad short, under the bar). The RL policy is BF-only.
version: 1
description: One forward or backward brachiation, each with recovery from Z.

subtrees:
  wait_settled:
    doc: >
      Wait (no torque) until both joint rates have stayed below rate_rad_s for hold_s;
      FAILURE after timeout_s.
    params: {rate_rad_s: 0.3, hold_s: 0.5, timeout_s: 40.0}
    root:
      timeout:
        name: wait until settled
        duration_s: $timeout_s
        child:
          failure_is_running:
            child: {settled: {rate_rad_s: $rate_rad_s, hold_s: $hold_s}}

  recover_forward:
    doc: >
      From rest in Z, swing ZF onto the bar ahead and catch it (ends at F). gap_plans: a
      folder of per-gap plans (docs/trees.md, "Irregular ladders"); empty: the 0.34 m plans.
    params: {controller: pd, gap_plans: ""}
    root:
      sequence:
        name: recover forward (Z -> ZF -> FC)
        memory: true
        children:
          - wait_settled: {}
          - at_fixed_point: {point: Z}
          # hold_s: like BF, the ZF plans end with the hook above the bar ahead, coming
          # down on the support arm's arc; the elbow angle is held until it touches
          - swing:
              behavior: ZF
              controller: $controller
              recovery: true
              hold_s: 0.4
              gap_plans: $gap_plans
          - catch: {kind: FC}
          - at_fixed_point: {point: F}

  recover_backward:
    doc: From rest in Z, swing ZB onto the bar behind and catch it (ends at B).
    params: {controller: pd}
    root:
      sequence:
        name: recover backward (Z -> ZB -> BC)
        memory: true
        children:
          - wait_settled: {}
          - at_fixed_point: {point: Z}
          - swing: {behavior: ZB, controller: $controller, recovery: true}
          - catch: {kind: BC}
          - at_fixed_point: {point: B}

  forward_brachiation:
    doc: >
      One bar forward: B -> BR -> BF -> FC -> F, then the front hook becomes the support
      (B again, one bar on). A missed catch (or a start in Z) recovers via Z -> ZF -> FC,
      flown by recovery_controller. gap_plans: a folder of per-gap plans for BF and ZF
      (docs/trees.md, "Irregular ladders"); empty: the 0.34 m plans.
    params:
      controller: pd
      recovery_controller: tvlqr
      pause_s: 0.0
      gap_plans: ""
      reseat_s: 0.0
    root:
      sequence:
        name: forward brachiation
        memory: true
        children:
          - selector:
              name: reach the bar ahead
              memory: true
              children:
                - sequence:
                    name: BR -> BF -> FC
                    memory: true
                    children:
                      - at_fixed_point: {point: B}
                      - idle: {duration_s: $pause_s}
                      - release: {kind: BR}
                      # hold_s: the BF plans end with the hook above the bar ahead, coming
                      # down on the support arm's arc; holding the final elbow angle until
                      # the hook touches the bar lands it whether the (unactuated) support
                      # arm runs early or late (measured: sigma_BR0 leaves +-0.04 rad in q1)
                      - swing:
                          behavior: BF
                          controller: $controller
                          hold_s: 0.4
                          gap_plans: $gap_plans
                      - catch: {kind: FC}
                      - at_fixed_point: {point: F}
                - retry:
                    num_failures: 2
                    child:
                      recover_forward: {controller: $recovery_controller, gap_plans: $gap_plans}
          - switch_support: {to: F}
          # a landing can pull the old support hook (now the back hook) out of its groove:
          # it rests beside it, the elbow 0.03 rad short of B's angle, and the next BR, with
          # nothing to lift, flings the elbow at 8-15 rad/s. Closing the elbow (-1.5 N m for
          # reseat_s) slides it back in; a seated hook stays seated (docs/rl.md)
          - catch:
              name: re-seat the back hook
              kind: FC
              idle_s: 0.0
              duration_s: $reseat_s
              torque_nm: 1.5

  backward_brachiation:
    doc: >
      One bar backward: F -> FR -> FB -> BC -> B, then the back hook becomes the support
      (F again, one bar back). A missed catch recovers via Z -> ZB -> BC, flown by
      recovery_controller.
    params: {controller: pd, recovery_controller: tvlqr, pause_s: 0.0}
    root:
      sequence:
        name: backward brachiation
        memory: true
        children:
          - selector:
              name: reach the bar behind
              memory: true
              children:
                - sequence:
                    name: FR -> FB -> BC
                    memory: true
                    children:
                      - at_fixed_point: {point: F}
                      - idle: {duration_s: $pause_s}
                      # FR throws the support hook off its bar for ~0.05 s and swings it
                      # back (acromonk_bt/behaviors/actions.py, RELEASE_PROFILES); when the
                      # hop is too small the front hook jams on its tip, the release times
                      # out after 0.3 s with both hooks seated, and it is tried again
                      - retry:
                          num_failures: 4
                          child: {release: {kind: FR}}
                      - swing: {behavior: FB, controller: $controller}
                      - catch: {kind: BC}
                      - at_fixed_point: {point: B}
                - retry:
                    num_failures: 2
                    child: {recover_backward: {controller: $recovery_controller}}
          - switch_support: {to: B}
