# expect: 4: '/mission/flag' holds a boolean
blackboard:
  /mission/flag: true
root: {check: {key: /mission/flag, op: '==', value: 1}}
