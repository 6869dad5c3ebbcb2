"""OpenModelica (omc) as a second, independent compiler of the library: run scripts, check, simulate, query annotations."""
