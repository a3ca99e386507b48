# expect: 4: '/mission/label' holds a string
blackboard:
  /mission/label: abc
root: {check: {key: /mission/label, op: '<', value: 3}}
