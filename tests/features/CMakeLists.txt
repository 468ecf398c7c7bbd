# Tests of the features area; owners add their files and libraries here.
