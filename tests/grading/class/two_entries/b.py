"""two_entries/b.py: one of two scripts and no catch.py -> no_entry."""
print("b")
