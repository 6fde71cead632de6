// (to be written: benchmark figures)
