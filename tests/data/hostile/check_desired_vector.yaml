# expect: 2: '/cmd/desired_x' holds a vector
root: {check: {key: /cmd/desired_x, op: '==', value: 0}}
