// How many remote endpoints a reader or writer is matched with now (its current subscription / publication
// matched count): the readiness checks of the services and the tests ask this.
#pragma once
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

namespace cs::dds {

inline int matched_count(eprosima::fastdds::dds::DataWriter* w) {
  eprosima::fastdds::dds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}

inline int matched_count(eprosima::fastdds::dds::DataReader* r) {
  eprosima::fastdds::dds::SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count;
}

}  // namespace cs::dds
