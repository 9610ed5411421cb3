# MPI test programs (own main, failures reduced across ranks); added with the decomposition issue.
