# expect: 2: include 'plans' is not a file
include: [plans]
root: {idle: {duration_s: 1.0}}
