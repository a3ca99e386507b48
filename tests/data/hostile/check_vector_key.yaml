# expect: 2: blackboard key '/state/x' holds a vector; check compares numbers
root: {check: {key: /state/x, op: '>', value: 0}}
