# expect: 2: '/state/valid' holds a boolean
root: {check: {key: /state/valid, op: '==', value: 1}}
