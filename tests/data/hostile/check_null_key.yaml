# expect: 4: '/mission/next' holds a null
blackboard:
  /mission/next: null
root: {check: {key: /mission/next, op: '<', value: 3}}
