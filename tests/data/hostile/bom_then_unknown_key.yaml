# expect: 3: unknown key 'rooot'
version: 1
rooot: {idle: {duration_s: 1}}
