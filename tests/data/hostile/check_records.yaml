# expect: 2: '/swing/records' holds a list of swing records
root: {check: {key: /swing/records, op: '>=', value: 1}}
