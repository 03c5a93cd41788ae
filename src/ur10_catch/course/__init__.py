"""The course's own interface to the arm: URScript (grammar, checker, interpreter) and programs run on a World."""
