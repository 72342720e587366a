"""The workflow's data flow: config -> validated grid -> chunks -> sweeps; costs; campaign
parts and their archive; the decide loop; publish."""
