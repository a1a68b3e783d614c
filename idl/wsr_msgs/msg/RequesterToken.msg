# The requester token of one 5 GHz channel: only its holder sends requests. Every requester publishes
# its view of the token every heartbeat; the holder's own samples renew its lease.
# Topic /wsr/requester_token.

uint8 ORIGIN_FREE=0
uint8 ORIGIN_CLAIM=1
uint8 ORIGIN_HANDOVER=2      # priority over CLAIM at equal seq

std_msgs/Header header       # stamp = sender's wall clock (information only)
uint16 channel               # 5 GHz channel number the token is for
string sender                # requester (robot name) that published this sample
bool sender_wants            # the sender wants a turn
uint64 seq                   # token generation: +1 per claim, handover or release
string holder                # robot holding the token; "" = free
uint8 origin                 # ORIGIN_*
uint32 lease_remaining_us    # holder's lease left when sent: relative, robot clocks differ
