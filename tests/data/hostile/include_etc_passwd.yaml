# expect: 2: include '/etc/passwd' is outside the folders a mission may read
include: [/etc/passwd]
root: {idle: {duration_s: 1.0}}
