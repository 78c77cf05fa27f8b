# lfh-bench (transport first; actor, learner, relabeler modes come with their issues)
