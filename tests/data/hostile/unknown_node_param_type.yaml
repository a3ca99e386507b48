# expect: 2: unknown node type 'Idle'
root: {Idle: {duration_s: 1}}
