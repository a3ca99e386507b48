# expect: 2: 'value' = True is not a number
root: {check: {key: /mission/bar, op: '==', value: true}}
