# Building blocks of brachiation (paper Sec. III-A), included by the shipped missions.
# Fixed points: Z (hanging), B (swing hook on the bar behind), F (on the bar ahead).
# Recoveries fly their own controller, tvlqr unless a mission says otherwise: a ZF (~3 s) or
# ZB (~4 s) from rest swings up with the shoulder unactuated, and only full-state feedback
# corrects its drift on the way (measured, recovery_demo: ZF with tvlqr lands 10/10 seeds;
# with pd the first ZF lands in 8/10 and the mission completes 9/10; with the 4.1 s ZF plans
# 7/10, the ZF 0.1 rad short, under the bar). The RL policy is BF-only.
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

  swing_up_forward:
    doc: >
      From rest in Z, swing ZF onto the bar ahead and catch it (ends at F). gap_plans: a
      folder of per-gap plans (docs/trees.md, "Irregular ladders"); empty: the 0.34 m plans.
    params: {controller: pd, gap_plans: ""}
    root:
      sequence:
        name: Z -> ZF -> FC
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

  swing_up_backward:
    doc: From rest in Z, swing ZB onto the bar behind and catch it (ends at B).
    params: {controller: pd}
    root:
      sequence:
        name: Z -> ZB -> BC
        memory: true
        children:
          - wait_settled: {}
          - at_fixed_point: {point: Z}
          - swing: {behavior: ZB, controller: $controller, recovery: true}
          - catch: {kind: BC}
          - at_fixed_point: {point: B}

  # The recoveries swing only from the hook that holds (docs/trees.md, "Which hook holds"):
  # a catch can miss with the swing hook holding the target bar and the support hook off its
  # own, while the estimate still hangs the robot from the old support. at_fixed_point Z
  # refuses that state (the robot is above its believed support), so the usual swing-up
  # does not start; swing_hook_holds then confirms that the swing hook holds, and it becomes
  # the support. Either way the recovery ends where the brachiation would have, one bar on,
  # so that missions count bars as written. After the switch to the hook that holds, a
  # missed swing fails the brachiation at the last check instead of trying the swing-up
  # from the new support, which would head for the bar after next.
  recover_forward:
    doc: >
      After a missed forward catch (or from Z), from rest: end at B one bar ahead of the
      support bar. Z -> ZF -> FC onto the bar ahead (tried twice), which then becomes the
      support; or, if the swing hook holds the bar ahead and the support has let go, that
      hook becomes the support and Z -> ZB -> BC takes the bar behind (tried twice).
    params: {controller: pd, gap_plans: ""}
    root:
      sequence:
        name: recover forward
        memory: true
        children:
          - selector:
              name: from the hook that holds
              memory: true
              children:
                - sequence:
                    name: the support holds
                    memory: true
                    children:
                      - retry:
                          num_failures: 2
                          child:
                            swing_up_forward: {controller: $controller, gap_plans: $gap_plans}
                      - switch_support: {to: F}
                - sequence:
                    name: the swing hook holds the bar ahead
                    memory: true
                    children:
                      - swing_hook_holds: {bar: ahead}
                      - switch_support: {to: F}
                      - failure_is_success:
                          child:
                            retry:
                              num_failures: 2
                              child: {swing_up_backward: {controller: $controller}}
          - at_fixed_point: {name: "recovered to B?", point: B}

  recover_backward:
    doc: >
      After a missed backward catch (or from Z), from rest: end at F one bar behind the
      support bar. Z -> ZB -> BC onto the bar behind (tried twice), which then becomes the
      support; or, if the swing hook holds the bar behind and the support has let go, that
      hook becomes the support and Z -> ZF -> FC takes the bar ahead (tried twice).
    params: {controller: pd}
    root:
      sequence:
        name: recover backward
        memory: true
        children:
          - selector:
              name: from the hook that holds
              memory: true
              children:
                - sequence:
                    name: the support holds
                    memory: true
                    children:
                      - retry:
                          num_failures: 2
                          child: {swing_up_backward: {controller: $controller}}
                      - switch_support: {to: B}
                - sequence:
                    name: the swing hook holds the bar behind
                    memory: true
                    children:
                      - swing_hook_holds: {bar: behind}
                      - switch_support: {to: B}
                      - failure_is_success:
                          child:
                            retry:
                              num_failures: 2
                              child: {swing_up_forward: {controller: $controller}}
          - at_fixed_point: {name: "recovered to F?", point: F}

  start_from_b:
    doc: >
      SUCCESS at B; from F the front hook first becomes the support (F on bar k is B on
      bar k+1); at Z SUCCESS too (the brachiation's recovery swings up); FAILURE elsewhere.
    root:
      selector:
        name: start from B
        memory: true
        children:
          - at_fixed_point: {point: B}
          - sequence:
              name: F is B from the other hook
              memory: true
              children:
                - at_fixed_point: {point: F}
                - switch_support: {to: F}
          - at_fixed_point: {name: "forward brachiation starts at Z, B or F", point: Z}

  # A mission's bar count says where the tree believes the robot is, not that it holds
  # there: a last landing can leave its hook resting on the bar outside its groove (seen in
  # the ground truth: it drops off moments later) while the count says done. Every shipped
  # mission ends with this check instead (docs/trees.md, "The mission's end"). It pushes
  # nothing: the catch ends only once its hook is seated (its seat phase, actions.Catch),
  # so here the robot has been seen seated already, and this says it still is.
  end_seated:
    doc: >
      The mission's end: both hooks seated at point (B or F), checked at zero torque from
      the estimate: the swing hook's mean offset from its bar over the last hold_s within
      tolerance_m (the support hook's groove is the estimate's pivot on its bar, so either
      hook out of its groove shows here), within within_s. A condition: no push.
    params: {point: B, hold_s: 0.1, within_s: 0.5, tolerance_m: 0.007}
    root:
      at_fixed_point:
        name: both hooks seated?
        point: $point
        tolerance_m: $tolerance_m
        hold_s: $hold_s
        within_s: $within_s

  # where the bar behind jams the hook (0.22 m: the elbow stalls at +2.5 N m, q2 -2.41 rad)
  # BR is tried once more at +3.0 N m; at the gaps where +2.5 N m lifts it the second try
  # never runs (acromonk_bt/eval/release.py flies the same, for the plans' x0)
  back_release:
    doc: BR from B at its profile's torque; if the hook jams, once more at 3 N m.
    root:
      selector:
        name: BR, harder if the hook jams
        memory: true
        children:
          - release: {kind: BR}
          - release: {name: BR 3 N m, kind: BR, torque_nm: 3.0}

  # A jammed FR (the front hook out of its groove, resting on the bar at 3.5 N m) is not
  # kicked again at once: the kick lifts the support hook, and with the front hook out of
  # its groove nothing holds (there_and_back seed 0, ground truth: both hooks off at the
  # second kick, the FB flown in free fall). At zero torque the front hook drops back into
  # its groove within 0.15 s and the next FR starts from rest in F, as the first did.
  front_release:
    doc: >
      FR from F; if the front hook stays on its bar, rest_s at zero torque (it drops back
      into its groove) and FR again, up to three more times.
    params: {rest_s: 0.5}
    root:
      selector:
        name: FR, after a rest if the hook jams
        memory: true
        children:
          - release: {kind: FR}
          - retry:
              num_failures: 3
              child:
                sequence:
                  name: rest, FR again
                  memory: true
                  children:
                    - idle: {name: let the front hook drop back, duration_s: $rest_s}
                    - release: {kind: FR}

  reseat_back_hook:
    doc: >
      Close the elbow (FC at 1.5 N m, no idle) for duration_s: the back hook slides back
      into its groove (the catch's seat phase then checks it there, on the bar behind).
    params: {duration_s: 0.5}
    root:
      catch:
        name: re-seat the back hook
        kind: FC
        bar: behind
        idle_s: 0.0
        duration_s: $duration_s
        torque_nm: 1.5

  # Each brachiation starts from whichever fixed point it finds. B with the support on bar
  # k and the swing hook on bar k-1 is F on bar k-1 seen from the other hook
  # (model.switch_support), so a switch_support with no motion turns one into the other;
  # from Z the recovery swings up. Any sequence of forward and backward brachiations then
  # composes as written, each moving the pair of bars the hooks hold by one.
  forward_brachiation:
    doc: >
      One bar forward: B -> BR -> BF -> FC -> F, then the front hook becomes the support
      (B again, one bar on). From F the front hook first becomes the support (F on bar k is
      B on bar k+1); from Z, or after a missed catch, recover_forward (flown by
      recovery_controller) ends at B one bar on. gap_plans: a folder of per-gap plans for
      BF and ZF (docs/trees.md, "Irregular ladders"); empty: the 0.34 m plans.
    params:
      controller: pd
      recovery_controller: tvlqr
      pause_s: 0.0
      gap_plans: ""
      hold_tolerance_rad: 0.02
    root:
      sequence:
        name: forward brachiation
        memory: true
        children:
          - start_from_b: {}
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
                      - back_release: {}
                      # hold_s: the BF plans end with the hook above the bar ahead, coming
                      # down on the support arm's arc; holding the final elbow angle until
                      # the hook touches the bar lands it whether the (unactuated) support
                      # arm runs early or late (measured: sigma_BR0 leaves +-0.04 rad in q1)
                      - swing:
                          behavior: BF
                          controller: $controller
                          hold_s: 0.4
                          hold_tolerance_rad: $hold_tolerance_rad
                          gap_plans: $gap_plans
                      - catch: {kind: FC}
                      - at_fixed_point: {point: F}
                      - switch_support: {to: F}
                # a landing can pull the old support hook (now the back hook) out of its
                # groove: it rests beside it, the elbow 0.03 rad short of B's angle, and the
                # next BR, with nothing to lift, flings the elbow at 8-15 rad/s (docs/rl.md).
                # FC's seat phase sees either hook out of its groove and pushes it home
                - recover_forward: {controller: $recovery_controller, gap_plans: $gap_plans}

  backward_brachiation:
    doc: >
      One bar backward: F -> FR -> FB -> BC -> B, then the back hook becomes the support
      (F again, one bar back). From B the back hook first becomes the support (B on bar k
      is F on bar k-1); from Z, or after a missed catch, recover_backward (flown by
      recovery_controller) ends at F one bar back.
    params: {controller: pd, recovery_controller: tvlqr, pause_s: 0.0}
    root:
      sequence:
        name: backward brachiation
        memory: true
        children:
          - selector:
              name: start from F
              memory: true
              children:
                - at_fixed_point: {point: F}
                - sequence:
                    name: B is F from the other hook
                    memory: true
                    children:
                      - at_fixed_point: {point: B}
                      - switch_support: {to: B}
                - at_fixed_point: {name: "backward brachiation starts at Z, B or F", point: Z}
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
                      # hop is too small the front hook comes out of its groove but jams on
                      # the bar, and the release times out after 0.3 s (front_release)
                      - front_release: {}
                      - swing: {behavior: FB, controller: $controller}
                      - catch: {kind: BC}
                      - at_fixed_point: {point: B}
                      - switch_support: {to: B}
                - recover_backward: {controller: $recovery_controller}

  # The flowing gait (issue 20, docs/impact.md): seen from the new support, FC's push into
  # the groove ahead is BR's lift of the hook behind (the same elbow direction). So the
  # landing needs no catch: the swing ends as the hook touches the bar ahead, the new hook
  # becomes the support, and the release torque starts at that contact, through the
  # impact. The release's own check (the elbow rate, from the estimated state) says the
  # old hook has let go; the BF then flies from the measured state, with no FC, no pause
  # and no separate BR after it.
  forward_brachiation_flow:
    doc: >
      One bar forward, flowing: from B (at rest, or at the contact of the last landing)
      the impact release (release BR at impact_torque_nm, from the contact, released once
      dq2 > 1.45 rad/s after impact_min_s and the elbow has turned impact_travel_rad) ->
      BF -> the hook touches the bar ahead -> it becomes the support (B one bar on, the hooks
      touching, the next impact release starts there). If the back hook still holds after
      impact_timeout_s: FC re-seats it and the ordinary BR lifts it (BR, then at 3 N m). A
      missed landing: recover_forward, as forward_brachiation.
    params:
      controller: pd
      recovery_controller: tvlqr
      impact_torque_nm: 2.5
      impact_min_s: 0.02
      impact_timeout_s: 0.3
      impact_travel_rad: 0.05
    root:
      sequence:
        name: forward brachiation (flow)
        memory: true
        children:
          - start_from_b: {}
          - selector:
              name: reach the bar ahead
              memory: true
              children:
                - sequence:
                    name: impact release -> BF -> touch
                    memory: true
                    children:
                      - at_fixed_point: {point: B}
                      - selector:
                          name: the landing's release, or the ordinary BR
                          memory: true
                          children:
                            # elbow_travel_rad: under the virtual robot's one-period delay
                            # the landing's own elbow transient passed the rate test while
                            # the old hook still sat on its bar (ground truth), and the BF
                            # then pulled against it until the elbow broke free at 20 rad/s
                            # (the delayed sim, tvlqr seeds 0-9: 1/10; with 0.05 rad 10/10)
                            - release:
                                name: impact release
                                kind: BR
                                torque_nm: $impact_torque_nm
                                min_duration_s: $impact_min_s
                                timeout_s: $impact_timeout_s
                                elbow_travel_rad: $impact_travel_rad
                            - sequence:
                                name: the back hook held
                                memory: true
                                children:
                                  - reseat_back_hook: {duration_s: 0.5}
                                  - back_release: {}
                      # touch_m 0: the touch starts the impact release, and seen in the
                      # estimated state 2 mm fired up to 34 ms before the real contact
                      # under the actuation delay (the release then swung a hook that had
                      # not landed; docs/trees.md, "The flowing gait"). The flow's own BF
                      # plans arrive lower (trajectories/forward_5x_flow/BF.yaml): the
                      # landing hands none of that height on to the next swing
                      - swing:
                          behavior: BF
                          controller: $controller
                          trajectory: ../../trajectories/forward_5x_flow/BF.{support}.csv
                          hold_s: 0.4
                          touch_m: 0.0
                      - at_fixed_point: {point: F}
                      - switch_support: {to: F}
                - recover_forward: {controller: $recovery_controller}
