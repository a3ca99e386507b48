# expect: 1: empty file
# nothing but comments
