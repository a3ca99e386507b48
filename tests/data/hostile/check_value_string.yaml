# expect: 2: 'value' = 'three' is not a number
root: {check: {key: /mission/bar, op: '==', value: three}}
