# expect: 1: empty file
# nothing else
