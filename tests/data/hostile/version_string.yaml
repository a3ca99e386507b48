# expect: 2: 'version' = '1' is not allowed
version: '1'
root: {idle: {duration_s: 1.0}}
