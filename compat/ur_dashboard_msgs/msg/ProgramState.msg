string STOPPED=STOPPED
string PLAYING=PLAYING
string PAUSED=PAUSED

string state
