#cp).
, Teg:  []
