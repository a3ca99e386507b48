# expect: 2: blackboard key 'bar' is never set
root: {check: {key: bar, op: '>', value: 0}}
