&a !b, c
