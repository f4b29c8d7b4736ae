'a', b
