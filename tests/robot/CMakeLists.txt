# Tests of the robot area; owners add their files and libraries here.
