# expect: 1: not a mapping
just a sentence
