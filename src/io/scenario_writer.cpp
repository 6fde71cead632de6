// scenario writer (in progress)
