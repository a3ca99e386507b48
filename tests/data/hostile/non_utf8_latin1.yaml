# expect: 2: not UTF-8 text (byte 0xe9)
name: café
root: {idle: {duration_s: 1.0}}
