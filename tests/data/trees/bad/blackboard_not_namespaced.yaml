# expect: 3: key 'goal' is not allowed here | namespaced
blackboard:
  goal: 5
root:
  idle: {duration_s: 1}
