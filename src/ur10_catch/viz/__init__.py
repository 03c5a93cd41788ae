"""What a person looks at: the PyBullet GUI's drawings, the readings as colours and lines, still pictures."""
