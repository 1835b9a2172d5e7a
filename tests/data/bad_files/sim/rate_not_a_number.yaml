rate: fast
