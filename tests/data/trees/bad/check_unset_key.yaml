# expect: 5: blackboard key '/mission/goal' is never set | did you mean '/mission/goal_bar'
blackboard:
  /mission/goal_bar: 4
root:
  check: {key: /mission/goal, op: ">=", value: 4}
