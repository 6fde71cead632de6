// (to be written: campaigns)
