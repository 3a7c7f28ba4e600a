# pqrl::learners: policies, REINFORCE, the quantum SVM, agents and the separation experiment.
pqrl_add_module(learners DEPENDS pqrl::envs Eigen3::Eigen nlohmann_json::nlohmann_json
                Threads::Threads fmt::fmt)
