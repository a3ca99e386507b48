# expect: 2: 'name' = ''
root: {idle: {name: '', duration_s: 1}}
