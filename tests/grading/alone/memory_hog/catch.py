"""memory_hog: allocates 50 MiB blocks without end -> sandbox_violation (the memory bound: MemoryError)."""
blocks = []
while True:
    blocks.append(bytearray(50 * 2**20))
