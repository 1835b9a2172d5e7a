# a range error: before, no line
step: 0.0005

rate: -5
