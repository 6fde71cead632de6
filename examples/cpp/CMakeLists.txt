# The C++ examples (issue 14): a robot loop around reactive::Controller.
