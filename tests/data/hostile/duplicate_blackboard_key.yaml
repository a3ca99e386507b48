# expect: 4: duplicate key '/mission/goal'
blackboard:
  /mission/goal: 1
  /mission/goal: 2
root: {idle: {duration_s: 1.0}}
