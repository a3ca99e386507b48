# expect: 2: 'idle' takes a mapping of parameters
root: {idle: [1, 2]}
