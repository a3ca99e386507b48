# Uses every structural feature: include, params, subtree calls, blackboard, composites.
version: 1
name: loader_features
include: [library.yaml]
params: {controller: pd, wait_s: 0.25}
ladder: {bars_m: [0.0, 0.30, 0.64, 1.06]}
start: {fixed_point: B, support_bar: 1, support: hook_2}
max_time_s: 12.5
blackboard:
  /mission/goal_bar: 3
root:
  sequence:
    name: main
    memory: true
    children:
      - pause: {duration_s: $wait_s}
      - pause: {name: short pause}
      - guarded_release: {limit_s: 2.0}
      - selector:
          memory: false
          children:
            - check: {key: /mission/bar, op: ">=", value: 3}
            - parallel:
                policy: success_on_one
                children:
                  - swing: {behavior: BF, controller: $controller}
                  - inverter: {child: {settled: {}}}
