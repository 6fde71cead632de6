# made by us for pathdeform tests
- image: ../tiny.pgm
