[a] , b
