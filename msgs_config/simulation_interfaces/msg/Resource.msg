# A resource given either by URI or by its content.

string uri
string resource_string      # the content; used only when uri is empty
