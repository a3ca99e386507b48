# expect: 2: 'op' = '=~' is not allowed
root: {check: {key: /mission/bar, op: '=~', value: 0}}
