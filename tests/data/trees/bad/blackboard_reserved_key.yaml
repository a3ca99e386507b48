# expect: 3: '/mission/bar' is set by the runner
blackboard:
  /mission/bar: 3
root:
  idle: {duration_s: 1}
