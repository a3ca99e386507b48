# expect: 3: '/mission/goal' = .nan is not a finite number
blackboard:
  /mission/goal: .nan
root: {idle: {duration_s: 1.0}}
