# Examples arrive with the learner issue.
