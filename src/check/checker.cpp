// (to be written: the independent checker)
