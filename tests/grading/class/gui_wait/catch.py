"""gui_wait: a tkinter window with a Start button, waiting for a click that never comes -> hung, with a
window open (the grader gives it a virtual display)."""
import tkinter

root = tkinter.Tk()
root.title("UR10 catcher")
tkinter.Button(root, text="Start", command=root.destroy).pack()
root.mainloop()
