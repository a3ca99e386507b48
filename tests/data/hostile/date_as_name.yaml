# expect: 2: 'name' = datetime.date(2001, 2, 3) is not a string
name: 2001-02-03
root: {idle: {duration_s: 1.0}}
