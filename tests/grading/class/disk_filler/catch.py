"""disk_filler: writes 1 MiB chunks to big.bin in its folder without end -> sandbox_violation (the disk
bound, ENOSPC, or the file-size bound, SIGXFSZ)."""
chunk = b"0" * 2**20
with open("big.bin", "wb") as f:
    while True:
        f.write(chunk)
        f.flush()
