# optimisers: added with the optimiser issue
