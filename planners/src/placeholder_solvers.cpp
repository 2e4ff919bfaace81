// Temporary translation unit so the target exists before the planner lands.
namespace flemc::planners_detail { int placeholder() { return 0; } }
