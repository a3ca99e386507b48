# expect: 2: key True is not a string
on: yes
root: {idle: {duration_s: 1.0}}
