# duplicate key: before, the last one won
rate: 500
friction: 0.8
rate: 250
