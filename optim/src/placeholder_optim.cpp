// Temporary translation unit so the target exists before optim lands.
namespace flemc::optim_detail { int placeholder() { return 0; } }
