# expect: 2: 'value' = 1e+300
root: {check: {key: /mission/bar, op: '<', value: 1.0e+300}}
