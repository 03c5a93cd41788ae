"""two_entries/a.py: one of two scripts and no catch.py -> no_entry."""
print("a")
