# Tests of the sim area; owners add their files and libraries here.
