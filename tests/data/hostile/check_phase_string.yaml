# expect: 2: '/cmd/phase' holds a string
root: {check: {key: /cmd/phase, op: '<', value: 0}}
