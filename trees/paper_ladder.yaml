# Forward brachiation across the paper's range of gaps (0.22-0.58 m), issue 16: gaps 0.22,
# 0.45, 0.30, 0.58 m (bars 0, 0.22, 0.67, 0.97, 1.55), so the three BFs fly 0.22 -> 0.45,
# 0.45 -> 0.30 (onto a nearer bar) and 0.30 -> 0.58 m, with recovery. 0.58 m is the last
# gap: BR from B at 0.58 m flings hook_2's elbow to 11.5 rad/s (docs/trees.md). Every
# swing flies the plan made for the gaps around its support bar (gap_plans:
# trajectories/paper_ladder/, made by `acromonk trajopt all`, or
#   acromonk trajopt all --ladder trees/paper_ladder.yaml --fast --out trajectories/paper_ladder
# ): gap_plan_pace fast, each plan solved from the shipped 0.34 m plan of its behaviour and
# arm with IPOPT's warm-start options, T free in 1.5-8 s (BF 1.8-2.0 s, ZF 2.9 s; the
# straight-line start gives no plan onto the nearer bar). BF from the release state the
# contact scene measures at the gap behind, to the arc approach above the bar ahead; ZF (the
# recovery) from rest to the same end. The robot starts in B: hook_2 on bar 0, hook_1
# supporting on bar 1. pause_s: 1 s at rest in B before each BR (the plans start at the
# release from rest). The last BF (0.30 -> 0.58 m) ends with the elbow 0.035 rad straighter
# than the others' arrival (planning.retarget.GAP_ARRIVAL_ELBOW_BY_AHEAD): at +0.015 rad, as
# on the nearer bars, its hook stopped on top of bar 4, the groove 15.5-19.1 mm above the bar's
# centre, and needed the catch's seat pushes (one delayed-scene flight in 40 was thrown off);
# now it drops into its groove during the paper's catch (docs/trees.md, "The landing onto
# 0.58 m").
version: 1
name: paper_ladder
description: Three forward brachiations on gaps of 0.22, 0.45, 0.30, 0.58 m, per-gap plans, recovery.
include: [lib/brachiation.yaml]
params: {controller: pd, recovery_controller: tvlqr, pause_s: 1.0, gap_plan_pace: fast}
ladder: {bars_m: [0.0, 0.22, 0.67, 0.97, 1.55]}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 240
root:
  sequence:
    name: paper ladder
    memory: true
    children:
      - repeat:
          num_success: 3
          child:
            forward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
              gap_plans: paper_ladder
      - check: {key: /mission/bar, op: "==", value: 4}
      - end_seated: {point: B}
